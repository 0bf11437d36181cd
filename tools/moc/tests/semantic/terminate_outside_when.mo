model M
  Real x(start = 1);
equation
  der(x) = -x;
  terminate("done");
end M;
