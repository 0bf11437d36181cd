model M
  discrete Real a;
equation
  when time > 1 then
    a = 1;
    a = 2;
  end when;
end M;
