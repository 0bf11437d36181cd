model M
  parameter Real n = 2;
  Real x[n];
equation
  x = fill(1, 2);
end M;
