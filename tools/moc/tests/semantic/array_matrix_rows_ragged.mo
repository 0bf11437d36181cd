model M
  Real A[2, 2];
equation
  A = [1, 2; 3];
end M;
