model M
  Real A[2, 2];
equation
  A = identity(2.0);
end M;
