model M
  Real A[2, 2];
equation
  A = diagonal({{1, 2}, {3, 4}});
end M;
