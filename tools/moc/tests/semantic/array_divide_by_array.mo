model M
  Real x[2];
equation
  x = {1, 2} / {3, 4};
end M;
