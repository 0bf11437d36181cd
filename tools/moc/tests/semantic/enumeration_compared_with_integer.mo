model M
  type E = enumeration(a, b);
  E e = E.a;
  Boolean first = e == 1;
end M;
