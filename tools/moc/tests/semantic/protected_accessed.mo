model A
  Real x = 1;
protected
  Real y = 2;
end A;
model M
  A a;
  Real z;
equation
  z = a.y;
end M;
