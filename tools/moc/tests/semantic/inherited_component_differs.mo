model M
  model Base
    Real x = 2;
  end Base;
  Real x = 3;
  extends Base;
end M;
