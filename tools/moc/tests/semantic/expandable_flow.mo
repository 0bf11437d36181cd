model M
  expandable connector EC
    Real e;
    flow Real f;
  end EC;
  EC ec;
end M;
