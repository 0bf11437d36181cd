model M
  model A
    parameter Real k[2] = {1, 2};
    Real y = k[1] + k[2];
  end A;
  A a(k = 3);
end M;
