model M
  connector C
    Real e;
    flow Real f;
  protected
    Real g;
  end C;
  C c;
end M;
