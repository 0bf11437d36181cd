package P
  constant Real k = 2;
  encapsulated model M
    Real y = k;
  end M;
end P;
