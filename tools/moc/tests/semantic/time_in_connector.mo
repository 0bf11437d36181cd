model M
  connector C
    Real e = time;
    flow Real f;
  end C;
  C c;
end M;
