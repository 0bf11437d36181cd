model M
  parameter Boolean on = true;
  Real x;
equation
  on = x;
end M;
