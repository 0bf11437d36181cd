model M
  connector C
    Real e;
    flow Real f;
    output Real x;
  end C;
  input C c;
end M;
