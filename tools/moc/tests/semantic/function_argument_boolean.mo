model M
  parameter Boolean on = true;
  Real y = sin(on);
end M;
