model M
  parameter Integer n = 1;
  Real x = 2 if n;
end M;
