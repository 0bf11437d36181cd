model M
  Real x[3];
  Real y[3];
equation
  x = {1, 2, 3};
  y = x[2:4];
end M;
