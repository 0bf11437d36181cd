model M
  expandable connector EC
    Real x;
  end EC;
  EC ec;
  Real y = ec.x;
end M;
