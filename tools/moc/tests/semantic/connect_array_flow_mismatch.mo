connector A
  Real v[2];
  flow Real i[2];
end A;
connector B
  Real v[2];
  Real i[2];
end B;
model M
  A a;
  B b;
equation
  connect(a, b);
end M;
