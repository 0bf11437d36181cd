model M
  Real x[2](each start = {1, 2});
equation
  der(x) = -x;
end M;
