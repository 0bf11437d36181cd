model M
  class A
    Real x = 2.0;
    class B
      Real y = 3.0;
    end B;
  end A;
  A.B ab;
end M;
