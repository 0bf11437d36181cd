model M
  model A
    parameter Real k = 1;
    Real y = k * time;
  end A;
  A a[2](k = {1, 2, 3});
end M;
