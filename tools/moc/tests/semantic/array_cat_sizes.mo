model M
  Real A[2, 3];
equation
  A = cat(1, {{1, 2}}, {{1, 2, 3}});
end M;
