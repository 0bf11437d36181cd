model M
  model Base
    model A
      Real x = 2;
    end A;
  end Base;
  model A
    Real x = 3;
  end A;
  extends Base;
  A a;
end M;
