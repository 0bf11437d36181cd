model A
  Real x = 2;
end A;
model B
protected
  extends A;
end B;
model M
  B b;
  Real y = b.x;
end M;
