model M
  parameter Boolean on = true;
  Real x;
equation
  x = 1 + on;
end M;
