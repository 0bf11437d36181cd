model M
  expandable connector EC
  end EC;
  connector RealInput = input Real;
  model A
    RealInput ri;
  end A;
  EC ec;
  A a;
equation
  connect(a.ri, ec.ri);
end M;
