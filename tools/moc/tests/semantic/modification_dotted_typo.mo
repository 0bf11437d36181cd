model M
  model C
    Real X;
  end C;
  model D
    C c;
  equation
    c.X = 1;
  end D;
  extends D(c.x(nominal = 2));
end M;
