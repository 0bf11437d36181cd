model M
  Real x(start = 1);
equation
  der(x) = -x;
  when time > 1 then
    x = 0;
  end when;
end M;
