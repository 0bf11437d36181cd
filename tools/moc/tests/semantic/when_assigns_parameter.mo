model M
  parameter Real k = 1;
  Real x;
equation
  x = k;
  when time > 1 then
    k = 2;
  end when;
end M;
