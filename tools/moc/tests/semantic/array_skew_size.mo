model M
  Real A[3, 3];
equation
  A = skew({1, 2});
end M;
