model A
protected
  model B
    Real x = 1;
  end B;
end A;
model M
  A.B b;
end M;
