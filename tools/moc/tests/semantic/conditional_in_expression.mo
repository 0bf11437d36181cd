model M
  parameter Boolean use_x = true;
  Real x = 2 if use_x;
  Real y = x + 1;
end M;
