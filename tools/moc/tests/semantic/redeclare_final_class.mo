model M
  model A
    final replaceable model B
      Real x = 2;
    end B;
    B b;
  end A;
  model C
    Real x = 3;
  end C;
  A a(redeclare model B = C);
end M;
