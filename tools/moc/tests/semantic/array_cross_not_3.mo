model M
  Real y[3];
equation
  y = cross({1, 2}, {3, 4});
end M;
