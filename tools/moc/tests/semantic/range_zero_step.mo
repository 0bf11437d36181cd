model M
  Real x[3];
equation
  x = 1:0:3;
end M;
