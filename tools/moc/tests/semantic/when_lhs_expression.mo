model M
  Real x;
equation
  when time > 1 then
    x + 1 = 2;
  end when;
end M;
