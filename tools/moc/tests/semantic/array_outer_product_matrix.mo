model M
  Real A[2, 2];
equation
  A = outerProduct({{1, 2}}, {3, 4});
end M;
