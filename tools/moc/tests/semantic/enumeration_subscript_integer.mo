model M
  type E = enumeration(a, b, c);
  Real x[E] = {1, 2, 3};
  Real y = x[1];
end M;
