model M
  Real x[2];
  Boolean b;
equation
  x = {time, 2 * time};
  b = x > {1, 1};
end M;
