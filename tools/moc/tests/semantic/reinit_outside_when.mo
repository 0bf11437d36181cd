model M
  Real x(start = 1);
equation
  der(x) = -x;
  reinit(x, 0);
end M;
