model M
  parameter Boolean on = true;
  Real y = if on < 1.5 then 1 else 0;
end M;
