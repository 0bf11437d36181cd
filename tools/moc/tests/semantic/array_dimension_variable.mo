model M
  Integer n = 2;
  Real x[n];
equation
  x = {1, 2};
end M;
