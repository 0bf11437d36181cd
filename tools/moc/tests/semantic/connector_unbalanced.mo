model M
  connector C
    Real e;
    Real g;
    flow Real f;
  end C;
  C c;
end M;
