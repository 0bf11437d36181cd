model M
  Real x[3];
  Real y;
equation
  x = {1, 2, 3};
  y = x[4];
end M;
