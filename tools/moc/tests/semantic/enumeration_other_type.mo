model M
  type E = enumeration(a, b);
  type F = enumeration(a, b);
  E e = F.a;
end M;
