model M
  Real x[3];
equation
  x = transpose({1, 2, 3});
end M;
