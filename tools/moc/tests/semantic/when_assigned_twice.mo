model M
  discrete Real a;
equation
  when time > 1 then
    a = 1;
  end when;
  when time > 2 then
    a = 2;
  end when;
end M;
