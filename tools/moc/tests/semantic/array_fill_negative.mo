model M
  Real x[2];
equation
  x = fill(1, -1);
end M;
