model Base
  Integer x = y;
end Base;
model Derived
  Integer y = 2;
  extends Base;
end Derived;
model M
  Derived d;
end M;
