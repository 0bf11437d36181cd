model M
  expandable connector EC
  end EC;
  connector C
    Real e;
    flow Real f;
  end C;
  EC ec;
  C c;
equation
  connect(ec, c);
end M;
