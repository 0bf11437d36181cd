model Outer
  model A
    Real x = 1;
  end A;
end Outer;
model M
  import Outer.A;
  A a;
end M;
