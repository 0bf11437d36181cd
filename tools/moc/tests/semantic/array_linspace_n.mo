model M
  Real x[1];
equation
  x = linspace(0, 1, 1);
end M;
