connector A
  Real v[2];
  flow Real i[2];
end A;
connector B
  Real v[3];
  flow Real i[3];
end B;
model M
  A a;
  B b;
equation
  connect(a, b);
end M;
