model M
  Real x(each start = 1);
equation
  der(x) = -x;
end M;
