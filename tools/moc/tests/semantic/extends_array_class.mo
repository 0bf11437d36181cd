model M
  model A
    Real x = 1;
  end A;
  model A3 = A[3];
  model B
    extends A3;
  end B;
  B b;
end M;
