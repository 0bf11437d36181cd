model M
  Real x;
  Real y;
equation
  x = time;
  der(y) = 1;
  when time > 1 then
    reinit(x, 0);
  end when;
end M;
