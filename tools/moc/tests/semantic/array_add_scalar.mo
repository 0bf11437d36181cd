model M
  Real x[3];
equation
  x = {1, 2, 3} + 1;
end M;
