connector C
  Real v[3];
  flow Real i[2];
end C;
model M
  C c;
end M;
