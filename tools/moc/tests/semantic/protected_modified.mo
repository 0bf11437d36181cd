model A
  Real x = 1;
protected
  parameter Real k = 2;
end A;
model M
  A a(k = 3);
end M;
