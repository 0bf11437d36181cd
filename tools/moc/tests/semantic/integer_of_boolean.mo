model M
  parameter Boolean on = true;
  parameter Integer n = integer(on);
  Real x = n;
end M;
