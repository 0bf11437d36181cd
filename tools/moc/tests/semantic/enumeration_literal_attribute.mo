model M
  type E = enumeration(low, start);
  E e = E.low;
end M;
