model M
  type E = enumeration(a, b);
  E e = E.a;
  Integer k = e + 1;
end M;
