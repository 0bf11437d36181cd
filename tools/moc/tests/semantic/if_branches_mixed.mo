model M
  parameter Boolean on = true;
  Real y = if time > 1 then on else 1.0;
end M;
