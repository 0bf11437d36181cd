model M
  Integer n = 3;
  Real x[3];
equation
  x = linspace(0, 1, n);
end M;
