model M
  Real x = time;
  Integer n = integer(x);
end M;
