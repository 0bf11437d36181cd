model M
  Real x[2](each start = 0);
equation
  der(2 * x) = {1, 1};
end M;
