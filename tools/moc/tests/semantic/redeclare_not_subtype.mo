model M
  model A
    Real x = 1;
  end A;
  model B
    Real x = 2;
    Real y = 3;
  end B;
  model C
    replaceable model D = B;
    D d;
  end C;
  C c(redeclare model D = A);
end M;
