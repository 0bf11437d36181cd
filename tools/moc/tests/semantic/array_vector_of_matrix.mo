model M
  Real x[4];
equation
  x = vector({{1, 2}, {3, 4}});
end M;
