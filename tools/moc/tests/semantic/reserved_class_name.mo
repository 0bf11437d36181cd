model M
  model Real
    Real x = 1;
  end Real;
  Real y = 2;
end M;
