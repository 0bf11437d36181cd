model M
  Real y;
equation
  y = scalar({1, 2});
end M;
